"""fluid package."""
