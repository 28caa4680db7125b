# hostile: nothing but comments
# a
# b
