"""collision stage."""
