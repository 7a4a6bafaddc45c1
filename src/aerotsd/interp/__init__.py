"""aerotsd.interp"""
