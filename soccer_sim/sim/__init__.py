"""The simulator core: field and rules specs, geometry, observations, sensing and the
pymunk world. Everything else in soccer_sim is built on this package; it imports
nothing above it (and never pygame).
"""
