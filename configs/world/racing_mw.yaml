# Racing MW: the Racing arena flown through its 7 gates in order (one case).
name: map
file: racing_mw
