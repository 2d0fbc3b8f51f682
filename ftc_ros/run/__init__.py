"""A run: parameters to core objects (scenario), the plant's and the controller's run, changes at sim
times, the lossy link, the in-process simulator, the one executor of many runs, the core benchmark.
"""
