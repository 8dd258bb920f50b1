"""Recording: rerun .rrd files (all rerun calls live in rerun.py) and parquet traces."""
