# The assessment module arrives with its issue.
