"""aerotsd.geometry"""
