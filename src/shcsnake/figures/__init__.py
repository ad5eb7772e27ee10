"""Figures of the paper, one module per figure (no file I/O, no global rcParams)."""
