size: {limit_bytes: 129}
