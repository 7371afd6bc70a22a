function [X, Y, residual_FR, M, c] = dqverify_axyb_bruteforce(A, B, C, hermitian)
%DQVERIFY_AXYB_BRUTEFORCE  Minimal-norm least-squares solution of AX - YB = C by brute force.
%
%   [X, Y] = dqverify_axyb_bruteforce(A, B, C)
%   [X, Y, residual_FR] = dqverify_axyb_bruteforce(A, B, C)
%   [X, Y, residual_FR, M, c] = dqverify_axyb_bruteforce(A, B, C, hermitian)
%
%   Written from the definitions of the dqverify corpus README (dqverify.vectors/1) alone, as an
%   outside implementer would: it is a reference for the corpus families `axyb` (paper axyb,
%   Theorem 3.5 with corrected signs) and, with HERMITIAN true, `axyb-hermitian` (Theorem 3.6,
%   corrected).  Works in MATLAB and GNU Octave.
%
%   Layout.  A dual quaternion m x n matrix is a real array of size (8, m, n), component first, in
%   the order [st.1, st.i, st.j, st.k, I.1, I.i, I.j, I.k].  A is m x n, B is n x p, C is m x p;
%   the answers are X (n x p) and Y (m x n), in the same layout.
%
%   Method.  The unknowns are z = [X(:); Y(:)], every real component of X and then of Y.  The map
%   z -> AX - YB is real linear; its matrix M (8mp x 8(np + mn)) is built column by column by
%   applying the map to each unit unknown, with the dual quaternion matrix product written out
%   below.  The answer is z = pinv(M) * c with c = C(:): among the z that minimize ||M z - c||_2
%   the one of least ||z||_2, i.e. the least-squares solution of minimal F^R-norm
%   (||X||_FR^2 + ||Y||_FR^2).  For the Hermitian family every unit unknown is first projected by
%   herm(X) = (X + X^H) / 2, so M is the matrix of z -> A herm(X) - herm(Y) B (that is, M P with
%   P the orthogonal projector onto Hermitian pairs), and the answer is herm of pinv(M P) * c.
%
%   residual_FR is ||AX - YB - C||_FR at the answer: the square root of the sum of the squares of
%   all 8 real components of all entries (the norm, not its square).
%
%   Cost: M is 8mp x 8(np + mn) and pinv is an SVD of it, so this is meant for the small corpus
%   vectors (2 x 2 in the default export; n = 6 takes seconds, the --large vectors are out of reach).

if nargin < 4 || isempty(hermitian)
    hermitian = false;
end
check_dq(A, 'A');
check_dq(B, 'B');
check_dq(C, 'C');
m = size(A, 2);
n = size(A, 3);
p = size(B, 3);
if size(B, 2) ~= n || size(C, 2) ~= m || size(C, 3) ~= p
    error('dqverify_axyb_bruteforce: sizes do not conform: A is %d x %d, B is %d x %d, C is %d x %d', ...
          m, n, size(B, 2), p, size(C, 2), size(C, 3));
end
if hermitian && (m ~= n || n ~= p)
    error('dqverify_axyb_bruteforce: the Hermitian problem needs square A, B, C of one size');
end

nx = 8 * n * p;                 % number of real unknowns in X
ny = 8 * m * n;                 % number of real unknowns in Y
M = zeros(8 * m * p, nx + ny);
for col = 1:(nx + ny)
    z = zeros(nx + ny, 1);
    z(col) = 1;
    [Xe, Ye] = unpack(z, m, n, p, hermitian);
    R = dq_mul(A, Xe) - dq_mul(Ye, B);
    M(:, col) = R(:);
end
c = C(:);
z = pinv(M) * c;
[X, Y] = unpack(z, m, n, p, hermitian);
if nargout > 2
    R = dq_mul(A, X) - dq_mul(Y, B) - C;
    residual_FR = sqrt(sum(R(:) .^ 2));
end
end


function [X, Y] = unpack(z, m, n, p, hermitian)
% The unknown vector z = [X(:); Y(:)] as the pair (X, Y); projected onto Hermitian pairs if asked.
nx = 8 * n * p;
X = reshape(z(1:nx), [8, n, p]);
Y = reshape(z(nx + 1:end), [8, m, n]);
if hermitian
    X = (X + dq_ctranspose(X)) / 2;
    Y = (Y + dq_ctranspose(Y)) / 2;
end
end


function P = dq_mul(Q, R)
% Product of dual quaternion matrices (8, m, k) x (8, k, n): (a + b eps)(c + d eps) = ac + (ad + bc) eps,
% with every quaternion product keeping the order of its factors (i^2 = j^2 = k^2 = ijk = -1).
m = size(Q, 2);
n = size(R, 3);
st = q_mul(part(Q, 1:4), part(R, 1:4));
ad = q_mul(part(Q, 1:4), part(R, 5:8));
bc = q_mul(part(Q, 5:8), part(R, 1:4));
P = zeros(8, m, n);
for t = 1:4
    P(t, :, :) = reshape(st{t}, [1, m, n]);
    P(4 + t, :, :) = reshape(ad{t} + bc{t}, [1, m, n]);
end
end


function parts = part(Q, components)
% The real m x n matrices of the listed components of Q (reshape, not squeeze: m or n may be 1).
parts = cell(1, numel(components));
for t = 1:numel(components)
    parts{t} = reshape(Q(components(t), :, :), [size(Q, 2), size(Q, 3)]);
end
end


function p = q_mul(q, r)
% Quaternion matrix product of q = q0 + q1 i + q2 j + q3 k and r (cells of 4 real matrices):
% ij = k = -ji, jk = i = -kj, ki = j = -ik.
p = cell(1, 4);
p{1} = q{1} * r{1} - q{2} * r{2} - q{3} * r{3} - q{4} * r{4};
p{2} = q{1} * r{2} + q{2} * r{1} + q{3} * r{4} - q{4} * r{3};
p{3} = q{1} * r{3} - q{2} * r{4} + q{3} * r{1} + q{4} * r{2};
p{4} = q{1} * r{4} + q{2} * r{3} - q{3} * r{2} + q{4} * r{1};
end


function S = dq_ctranspose(Q)
% X^H: (X^H)_ij = conj(X_ji), the conjugate of a dual quaternion conjugating both parts.
signs = [1, -1, -1, -1, 1, -1, -1, -1];
S = zeros(8, size(Q, 3), size(Q, 2));
for t = 1:8
    S(t, :, :) = reshape(signs(t) * reshape(Q(t, :, :), [size(Q, 2), size(Q, 3)]).', [1, size(Q, 3), size(Q, 2)]);
end
end


function check_dq(Q, name)
if ~isnumeric(Q) || ~isreal(Q) || size(Q, 1) ~= 8 || ndims(Q) > 3
    error('dqverify_axyb_bruteforce: %s must be a real (8, m, n) array of dual quaternion components', name);
end
end
