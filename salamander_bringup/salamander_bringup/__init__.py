"""The salamander graph as a whole: which nodes it runs, on which domain and clock, and how it starts."""
