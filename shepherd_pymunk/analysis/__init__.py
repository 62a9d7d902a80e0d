"""Program analysis: the tree as shared nodes, value ranges, the exact simplifier and the readable form.

Imports the rooms below it, up to `engines` (to verify a simplification).
"""
