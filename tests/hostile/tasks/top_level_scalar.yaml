# hostile: a scalar document
just text
