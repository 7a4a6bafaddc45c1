"""aerotsd.multiblock"""
