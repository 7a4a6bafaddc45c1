"""aerotsd.aeroelastic"""
