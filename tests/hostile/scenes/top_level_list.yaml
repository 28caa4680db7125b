# hostile: a list document
- world
- case
