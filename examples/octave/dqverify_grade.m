function [failures, report] = dqverify_grade(corpus, solvers, select, outdir)
%DQVERIFY_GRADE  Grade a MATLAB/Octave implementation on a dqverify corpus (dqverify.vectors/1).
%
%   failures = dqverify_grade(CORPUS, SOLVERS)
%   failures = dqverify_grade(CORPUS, SOLVERS, SELECT)
%   [failures, report] = dqverify_grade(CORPUS, SOLVERS, SELECT, OUTDIR)
%
%   CORPUS is a directory written by `dqverify oracle export`.  The grader loads each vector's
%   .mat file (CORPUS/vectors/<id>.mat, in the order of MANIFEST.json), calls your solver on the
%   vector's inputs, and compares every output with the reference exactly as `dqverify oracle
%   verify` does (the corpus README, "One vector"):
%
%       error     = max |candidate - reference| over every entry and component of the output
%       tolerance = c * cond^cond_power * unit_roundoff * scale + bound
%
%   with c, cond, cond_power, unit_roundoff, scale from the vector (tolerance_*) and bound the
%   output's N_bound.  An output passes when error <= tolerance; it fails when it is missing, has
%   another size, is not real, or holds NaN or Inf.  Integer outputs (the quaternion rank) must
%   be equal.  A vector passes when every output passes.  For axyb and axyb-hermitian the
%   references are the minimal-F^R-norm least-squares X and Y, so an answer that solves the
%   equation (or has the least residual) but is not of minimal norm fails; inconsistent vectors
%   also grade residual_FR = ||AX - YB - C||_FR (the norm, not its square).
%
%   Values are real arrays: a dual quaternion m x n matrix is (8, m, n), component first, in the
%   order [st.1, st.i, st.j, st.k, I.1, I.i, I.j, I.k]; a quaternion matrix is (4, m, n); real
%   values have their plain size.  (MATLAB drops trailing singleton dimensions: an (8, m, 1)
%   array has size [8 m]; the references are loaded the same way, so sizes compare as they are.)
%
%   SOLVERS is either a struct with one function handle per family, the field name being the
%   family name with '-' replaced by '_' (axyb, axyb_hermitian, dqsys, products, qrank_pinv,
%   dq_eig, handeye, dq_exp_log), or one function handle used for every selected vector (SELECT is then
%   required).  Families without a solver are not graded (one line says so) unless SELECT names
%   them, and then their vectors fail.  The calling conventions, by family:
%
%       axyb, axyb-hermitian   [X, Y] = f(A, B, C)
%                              [X, Y, residual_FR] = f(A, B, C)   (inconsistent vectors)
%       dqsys                  X = f(A, B, C, D)      ([] for an equation the vector leaves out)
%       products               [XZ, XH, psi_X, psi_c_X] = f(X, Z)  (dual quaternion X, Z)
%                              [XZ, XH, R_X] = f(X, Z)              (quaternion X, Z)
%       qrank-pinv             [rank, pinv] = f(A)
%       dq-eig                 eigenvalues = f(A)     (2 x n: standard parts; dual parts)
%       handeye                X = f(A, B)            (operation handeye-axxb; A, B are k x 4 x 4)
%                              [X, Y] = f(A, B)       (operation handeye-axyb)
%       dq-exp-log             exp = f(x, operation)  (operations dq-exp, dq-exp-decoupled)
%                              log = f(x, operation)  (operations dq-log, dq-log-decoupled)
%                              x is one dual quaternion, (8, 1, 1), of size [8 1] once loaded;
%                              the operation string names the function and the convention
%
%   A solver may always define the longer output list: the grader asks for the outputs the
%   vector has (nargout), so a solver can tell the two handeye operations apart by nargout.
%   A solver that throws an error fails that vector (the message is printed).
%
%   SELECT (optional) is a cell array (or a comma-separated string) of family names and/or
%   vector ids; the vectors graded are the union.  Default: every vector with a solver.
%
%   OUTDIR (optional) also writes every answer as OUTDIR/<id>.mat (variables named like the
%   outputs), a candidate directory that `dqverify oracle verify CORPUS OUTDIR` grades too.
%
%   Prints one line per vector ("[pass] id: X err 2.2e-16 <= tol 3.8e-11; Y ..."), then a line
%   per family and a verdict.  Returns the number of failed vectors, and REPORT, a struct array
%   with fields id, family, passed, message, names, errors, tolerances (one entry per output).
%   A corpus that cannot be read, or a bad argument, is an error (dqverify_grade:usage).
%
%   Works in MATLAB (R2016b or newer: jsondecode) and GNU Octave (7 or newer).  It does not check
%   the SHA-256 sums of MANIFEST.json; `dqverify oracle verify` does.

if nargin < 2
    usage_error('needs CORPUS and SOLVERS: dqverify_grade(corpus, solvers [, select [, outdir]])');
end
if nargin < 3
    select = {};
end
if nargin < 4
    outdir = '';
end
if ~ischar(corpus) || exist(corpus, 'dir') ~= 7
    usage_error('corpus directory %s does not exist', to_text(corpus));
end
select = as_list(select);
if isa(solvers, 'function_handle')
    if isempty(select)
        usage_error('with one function handle, SELECT must name the families or vectors to grade');
    end
elseif ~isstruct(solvers) || numel(solvers) ~= 1
    usage_error('SOLVERS must be a function handle or a struct of function handles by family');
else
    known = {'axyb', 'axyb_hermitian', 'dqsys', 'products', 'qrank_pinv', 'dq_eig', 'handeye', 'dq_exp_log'};
    names = fieldnames(solvers);
    for k = 1:numel(names)
        if ~any(strcmp(names{k}, known))
            usage_error('SOLVERS has a field %s; families: %s', names{k}, strjoin(known, ', '));
        end
        if ~isa(solvers.(names{k}), 'function_handle')
            usage_error('SOLVERS.%s is not a function handle', names{k});
        end
    end
end
if ~ischar(outdir)
    usage_error('OUTDIR must be a directory name');
end
if ~isempty(outdir) && exist(outdir, 'dir') ~= 7
    [ok, msg] = mkdir(outdir);
    if ~ok
        usage_error('cannot create %s: %s', outdir, msg);
    end
end

ids = vector_ids(corpus);
vectors = cell(1, numel(ids));
families = cell(1, numel(ids));
for k = 1:numel(ids)
    path = fullfile(corpus, 'vectors', [ids{k} '.mat']);
    if exist(path, 'file') ~= 2
        usage_error('corpus file %s is missing', path);
    end
    try
        vectors{k} = load(path);
    catch err
        usage_error('cannot read %s: %s', path, err.message);
    end
    if ~isfield(vectors{k}, 'family') || ~isfield(vectors{k}, 'operation') || ~isfield(vectors{k}, 'tolerance_c')
        usage_error('%s is not a dqverify.vectors/1 vector', path);
    end
    families{k} = vectors{k}.family;
end
for k = 1:numel(select)
    if ~any(strcmp(select{k}, families)) && ~any(strcmp(select{k}, ids))
        usage_error('the corpus has no family or vector %s', select{k});
    end
end

failures = 0;
report = struct('id', {}, 'family', {}, 'passed', {}, 'message', {}, 'names', {}, 'errors', {}, 'tolerances', {});
order = {};
tally = zeros(0, 2);
skipped = {};
for k = 1:numel(ids)
    v = vectors{k};
    chosen = isempty(select) || any(strcmp(v.family, select)) || any(strcmp(ids{k}, select));
    if ~chosen
        continue
    end
    f = solver_for(solvers, v.family);
    if isempty(f) && isempty(select)
        if ~any(strcmp(v.family, skipped))
            skipped{end + 1} = v.family; %#ok<AGROW>
        end
        continue
    end
    entry = grade_one(v, ids{k}, f, outdir);
    report(end + 1) = entry; %#ok<AGROW>
    where = find(strcmp(v.family, order));
    if isempty(where)
        order{end + 1} = v.family; %#ok<AGROW>
        tally(end + 1, :) = [0, 0]; %#ok<AGROW>
        where = numel(order);
    end
    tally(where, 2) = tally(where, 2) + 1;
    if entry.passed
        tally(where, 1) = tally(where, 1) + 1;
        fprintf('[pass] %s: %s\n', entry.id, entry.message);
    else
        failures = failures + 1;
        fprintf('[FAIL] %s: %s\n', entry.id, entry.message);
    end
end
for k = 1:numel(skipped)
    fprintf('family %s: not graded (no solver for it)\n', skipped{k});
end
for k = 1:numel(order)
    fprintf('family %s: %d of %d passed\n', order{k}, tally(k, 1), tally(k, 2));
end
total = numel(report);
if total == 0
    usage_error('no vector of the corpus has a solver');
end
if failures > 0
    failed = {report(~[report.passed]).id};
    fprintf('verdict: FAIL (%d of %d vectors failed: %s)\n', failures, total, strjoin(failed, ', '));
else
    fprintf('verdict: PASS (all %d vectors)\n', total);
end
end


% --- one vector ---------------------------------------------------------------------------------
function entry = grade_one(v, id, f, outdir)
[in_names, out_names, extra] = io_names(v);
entry = struct('id', id, 'family', v.family, 'passed', false, 'message', '', ...
               'names', {out_names}, 'errors', inf(1, numel(out_names)), 'tolerances', zeros(1, numel(out_names)));
if isempty(f)
    entry.message = sprintf('no solver for family %s', v.family);
    return
end
args = cell(1, numel(in_names));
for k = 1:numel(in_names)
    if isfield(v, in_names{k})
        args{k} = v.(in_names{k});
    else
        args{k} = [];
    end
end
args = [args, extra];
answers = cell(1, numel(out_names));
try
    [answers{:}] = f(args{:});
catch err
    entry.message = sprintf('the solver raised an error: %s', one_line(err.message));
    return
end
% the first term of the tolerance, in the order the corpus README writes it
base = v.tolerance_c * v.tolerance_cond ^ v.tolerance_cond_power * v.tolerance_unit_roundoff * v.tolerance_scale;
parts = cell(1, numel(out_names));
passed = true;
for k = 1:numel(out_names)
    name = out_names{k};
    ref = v.(name);
    cand = answers{k};
    if strcmp(name, 'rank')                 % the one integer output: must be equal
        ok = isnumeric(cand) && isreal(cand) && numel(cand) == 1 && double(cand) == ref;
        err = inf;
        if ok
            err = 0;
        end
        limit = 0;
        parts{k} = line_of(name, err, limit, ok);
        if ~ok
            parts{k} = sprintf('%s (got %s, expected %d)', parts{k}, describe(cand), ref);
        end
    else
        limit = base + v.([name '_bound']);
        ok = false;
        err = inf;
        if ~isnumeric(cand) || ~isreal(cand)
            parts{k} = sprintf('%s is not a real numeric array (%s)', name, class(cand));
        elseif ~isequal(size(cand), size(ref))
            parts{k} = sprintf('%s has size %s, expected %s', name, size_text(size(cand)), size_text(size(ref)));
        else
            cand = double(cand);
            if isempty(ref)
                err = 0;
            elseif all(isfinite(cand(:)))
                err = max(abs(cand(:) - ref(:)));
            end                             % NaN or Inf in the answer: err stays Inf, the vector fails
            ok = err <= limit;
            parts{k} = line_of(name, err, limit, ok);
        end
    end
    entry.errors(k) = err;
    entry.tolerances(k) = limit;
    passed = passed && ok;
end
entry.passed = passed;
entry.message = strjoin(parts, '; ');
if ~isempty(outdir)
    s = struct();
    for k = 1:numel(out_names)
        if isnumeric(answers{k})
            s.(out_names{k}) = double(answers{k});
        end
    end
    save(fullfile(outdir, [id '.mat']), '-struct', 's', '-v7');
end
end


function [in_names, out_names, extra] = io_names(v)
% The inputs (in calling order) and outputs (in returning order) of a vector's operation, as the
% corpus README's family sections list them; EXTRA are arguments passed after the inputs.
extra = {};
switch v.operation
    case {'axyb', 'axyb-hermitian'}
        in_names = {'A', 'B', 'C'};
        out_names = {'X', 'Y'};
        if isfield(v, 'residual_FR')
            out_names{end + 1} = 'residual_FR';
        end
    case 'dqsys'
        in_names = {'A', 'B', 'C', 'D'};
        out_names = {'X'};
    case 'products'
        in_names = {'X', 'Z'};
        if isfield(v, 'psi_X')
            out_names = {'XZ', 'XH', 'psi_X', 'psi_c_X'};
        else
            out_names = {'XZ', 'XH', 'R_X'};
        end
    case 'qrank-pinv'
        in_names = {'A'};
        out_names = {'rank', 'pinv'};
    case 'dq-eig'
        in_names = {'A'};
        out_names = {'eigenvalues'};
    case 'handeye-axxb'
        in_names = {'A', 'B'};
        out_names = {'X'};
    case 'handeye-axyb'
        in_names = {'A', 'B'};
        out_names = {'X', 'Y'};
    case {'dq-exp', 'dq-exp-decoupled'}
        in_names = {'x'};
        out_names = {'exp'};
        extra = {v.operation};
    case {'dq-log', 'dq-log-decoupled'}
        in_names = {'x'};
        out_names = {'log'};
        extra = {v.operation};
    otherwise
        usage_error('vector %s has operation %s, which this grader does not know', v.id, v.operation);
end
for k = 1:numel(out_names)
    if ~isfield(v, out_names{k}) || ~isfield(v, [out_names{k} '_bound'])
        usage_error('vector %s lacks its output %s', v.id, out_names{k});
    end
end
% every value N of the file has N_bound: one that is neither an input nor a known output would go
% ungraded, so it is an error rather than a silent pass
fields = fieldnames(v);
for k = 1:numel(fields)
    name = regexprep(fields{k}, '_bound$', '');
    if ~strcmp(name, fields{k}) && ~any(strcmp(name, in_names)) && ~any(strcmp(name, out_names))
        usage_error('vector %s has a value %s that this grader does not know', v.id, name);
    end
end
end


function f = solver_for(solvers, family)
if isa(solvers, 'function_handle')
    f = solvers;
    return
end
field = strrep(family, '-', '_');
if isfield(solvers, field)
    f = solvers.(field);
else
    f = [];
end
end


% --- the corpus ---------------------------------------------------------------------------------
function ids = vector_ids(corpus)
% The vector ids in MANIFEST.json order (jsondecode), or the .mat files of vectors/ by name.
manifest = fullfile(corpus, 'MANIFEST.json');
if exist(manifest, 'file') ~= 2
    usage_error('%s has no MANIFEST.json; is it a dqverify corpus?', corpus);
end
if exist('jsondecode') %#ok<EXIST> (a builtin in Octave 7 and MATLAB R2016b)
    try
        document = jsondecode(fileread(manifest));
    catch err
        usage_error('cannot read %s: %s', manifest, one_line(err.message));
    end
    if ~isstruct(document) || ~isfield(document, 'schema') || ~ischar(document.schema) ...
            || ~strncmp(document.schema, 'dqverify.vectors/', 17) || ~isfield(document, 'vectors')
        usage_error('%s is not a dqverify.vectors manifest', manifest);
    end
    ids = document.vectors;
    if ischar(ids)
        ids = {ids};
    end
    if ~iscell(ids)
        usage_error('%s: "vectors" is not a list of ids', manifest);
    end
else
    listing = dir(fullfile(corpus, 'vectors', '*.mat'));
    ids = sort(regexprep({listing.name}, '\.mat$', ''));
end
ids = ids(:).';
if isempty(ids)
    usage_error('the corpus %s has no vectors', corpus);
end
for k = 1:numel(ids)        % ids name files: never a path out of vectors/ or the answer folder
    if ~ischar(ids{k}) || isempty(regexp(ids{k}, '^[a-z0-9][a-z0-9-]*$', 'once'))
        usage_error('%s: vector id %s is not of the form [a-z0-9][a-z0-9-]*', manifest, ...
                    one_line(num2str(ids{k})));
    end
end
end


% --- small helpers ------------------------------------------------------------------------------
function list = as_list(select)
if isempty(select)
    list = {};
elseif ischar(select)
    list = strtrim(strsplit(select, ','));
    list = list(~cellfun('isempty', list));
elseif iscell(select) && all(cellfun('isclass', select, 'char'))
    list = select(:).';
else
    usage_error('SELECT must be a cell array of names or a comma-separated string');
end
end


function text = line_of(name, err, limit, ok)
% 'X err 2.2e-16 <= tol 3.8e-11', as `dqverify oracle verify` prints it (Python's '.3g', 'inf')
relation = '>';
if ok
    relation = '<=';
end
text = sprintf('%s err %s %s tol %s', name, g3(err), relation, g3(limit));
end


function text = g3(x)
if isinf(x)
    text = 'inf';
else
    text = sprintf('%.3g', x);
end
end


function text = describe(value)
if isnumeric(value) && numel(value) == 1
    text = sprintf('%.17g', double(value));
else
    text = sprintf('of class %s and size %s', class(value), size_text(size(value)));
end
end


function text = size_text(dims)
text = sprintf('%dx', dims);
text = text(1:end - 1);
end


function text = one_line(text)
text = strtrim(regexprep(text, '\s+', ' '));
end


function text = to_text(value)
if ischar(value)
    text = value;
else
    text = sprintf('(a %s)', class(value));
end
end


function usage_error(varargin)
error('dqverify_grade:usage', ['dqverify_grade: ' varargin{1}], varargin{2:end});
end
