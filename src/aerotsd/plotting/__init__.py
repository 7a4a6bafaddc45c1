"""aerotsd.plotting: functions of result objects only."""
