# Lua API tests
