//! What makes two runs of one command the same run, for `--resume` and `merge`.
