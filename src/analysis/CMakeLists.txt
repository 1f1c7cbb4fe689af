# layer analysis: filled by its issue
