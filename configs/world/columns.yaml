# Columns: 101 vertical cylinders (r = 0.10 m) between floor and roof; case 0 is the public case.
name: map
file: columns
