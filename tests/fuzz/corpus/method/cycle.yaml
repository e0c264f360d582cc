base: fz1
#---
base: fz0
