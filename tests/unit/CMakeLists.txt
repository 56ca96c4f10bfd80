# Boost.Test unit tests
