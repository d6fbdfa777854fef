"""The shipped configs as package data (``rtdenoise.configs``): render (``data/``), bench, tune, train and tuned
params files. Paths inside them are relative to the working directory, as on the command line."""
