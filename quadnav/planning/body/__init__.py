"""planning/body stage."""
