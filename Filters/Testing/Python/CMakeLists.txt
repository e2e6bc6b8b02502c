# Python tests of the wrapped module
