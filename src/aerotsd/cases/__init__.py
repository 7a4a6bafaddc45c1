"""aerotsd.cases"""
