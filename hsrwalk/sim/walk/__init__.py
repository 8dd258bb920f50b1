"""One walk at the paper's 5 ms sample: set-up, vertical motion (constant or CPG), COM tracking,
physics, scoring (f, ZMP statistics, phases) and the trace; the Python loop and the compiled MuJoCo
loop, bit for bit alike."""
