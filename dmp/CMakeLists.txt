# The dmp module arrives with its issue.
