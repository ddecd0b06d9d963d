# The Document (load, save, atomic writes, every byte of hostile input) and TextInput; the
# Document tests also compile what they load.
sinew_test(io_tests sinew_model)
