"""Reading what a user gives a command: every input file through one reader, with a limit
on size each, text only, and one clean line naming the file and the reason.

The lowest room: imports nothing of the package.
"""
