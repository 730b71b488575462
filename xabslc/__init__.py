"""xabslc package."""
