# layer io: filled by its issue
