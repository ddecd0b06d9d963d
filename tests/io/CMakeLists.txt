# The Document (load, save, atomic writes, every byte of hostile input), TextInput, and
# SINEW_ASSERT (include/sinew/Assert.h, below every layer); the Document tests also compile
# what they load.
sinew_test(io_tests sinew_model)
