"""Thin rclpy adapters over the core: parameters and messages in, a core call, messages out."""
