"""cyjplan."""
