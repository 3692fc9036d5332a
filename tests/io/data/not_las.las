this is not a LAS file
