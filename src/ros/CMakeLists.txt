# layer ros: filled by its issue
