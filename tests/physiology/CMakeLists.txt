# The natural cubic spline, the Zajac force law and the motor neuron, on hand-derived values.
sinew_test(physiology_tests sinew_physiology)
