"""aerotsd.grid"""
