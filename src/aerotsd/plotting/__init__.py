"""aerotsd.plotting"""
