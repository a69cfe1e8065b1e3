"""Risk and trade-off: the RPN matrix and the weighted trade-off of the candidates."""
