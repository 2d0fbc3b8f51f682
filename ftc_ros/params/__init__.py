"""Every node's parameters: the rules (rules) and one declarative schema per node (schema), from which
declarations, --help, param describe, the checks and --set names are derived.
"""
