"""aerotsd.flutter"""
