# Racing arena: two storeys, mid floor with four holes, 65 columns, 7 gates; four single-segment cases.
name: map
file: racing
