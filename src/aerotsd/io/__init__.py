"""aerotsd.io"""
