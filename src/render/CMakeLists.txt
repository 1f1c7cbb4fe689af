# layer render: filled by its issue
