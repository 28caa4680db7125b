# hostile: a list document
- robot
- scene
