"""The derive flow: the registry of methods and the ``make derive`` driver."""
