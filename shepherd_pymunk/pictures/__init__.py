"""Pictures and recordings: matplotlib renders, the policy picture, Rerun recordings and their shared colours.

Imports any room but `learning`.
"""
