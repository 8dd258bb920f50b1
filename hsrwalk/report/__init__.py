"""Reports: the results table beside the paper's numbers, and the paper's figures from our runs."""
