"""aerotsd.structure"""
