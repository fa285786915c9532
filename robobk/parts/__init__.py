"""Printed parts (placeholder)."""
