function dqverify_grade_cli(varargin)
%DQVERIFY_GRADE_CLI  dqverify_grade for the shell: exits 0 (all pass), 1 (some fail) or 2 (bad input).
%
%   octave-cli --no-history --quiet --eval "addpath('examples/octave'); dqverify_grade_cli(ARGS)"
%   matlab -batch "addpath('examples/octave'); dqverify_grade_cli(ARGS)"
%
%   ARGS are those of dqverify_grade (corpus, solvers, select, outdir).  A bad argument or an
%   unreadable corpus prints one line on stderr and exits 2; this ends the MATLAB/Octave session.
try
    failures = dqverify_grade(varargin{:});
catch err
    fprintf(2, '%s\n', strtrim(regexprep(err.message, '\s+', ' ')));
    exit(2);
end
if failures > 0
    exit(1);
end
exit(0);
end
