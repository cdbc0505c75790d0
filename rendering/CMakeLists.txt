# The rendering module arrives with its issue.
