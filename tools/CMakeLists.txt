# The `levelice` command and the benchmark programs: thin, they parse
# arguments and call the layers.
