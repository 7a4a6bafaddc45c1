"""aerotsd.tsd"""
