function d = decomposition(A)
  % MATLAB's decomposition object, for Octave: the matrix itself (d\b is then A\b)
  d = A;
end
