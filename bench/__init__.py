"""hsrwalk benchmarks: ratios measured side by side in one run (`nox -s bench` or `python -m bench`)."""
