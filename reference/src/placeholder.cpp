// replaced by the reference module
