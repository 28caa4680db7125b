robot:
  name: irb140
