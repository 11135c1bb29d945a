"""The brim command line."""
