# Office STAND-IN (the paper's map is not public): four rooms, doors, furniture.
name: map
file: office
