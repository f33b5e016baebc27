"""The benchmarks: the frozen step against LAMMPS's own styles (frozen), what users' runs cost
end to end (users), and the record in doc/performance.md (record)."""
