"""MCAP bags as ``ros2 bag record -s mcap`` writes them, and reading runs back from them."""
