"""Quaternion convention (w, x, y, z), Hamilton product, body -> world."""

from __future__ import annotations

import math

import pytest
import torch

from pafl.math3d import quat_from_yaw, quat_mul, quat_to_matrix, wrap_angle, yaw_of


def _random_unit(n: int, seed: int = 0) -> torch.Tensor:
    q = torch.randn(n, 4, generator=torch.Generator().manual_seed(seed), dtype=torch.float64)
    return q / q.norm(dim=-1, keepdim=True)


def _conj(q: torch.Tensor) -> torch.Tensor:
    return q * torch.tensor([1.0, -1.0, -1.0, -1.0], dtype=q.dtype)


def test_hamilton_basis_products():
    one, i, j, k = torch.eye(4)
    torch.testing.assert_close(quat_mul(i, j), k)
    torch.testing.assert_close(quat_mul(j, k), i)
    torch.testing.assert_close(quat_mul(k, i), j)
    torch.testing.assert_close(quat_mul(j, i), -k)
    for b in (i, j, k):
        torch.testing.assert_close(quat_mul(b, b), -one)
    torch.testing.assert_close(quat_mul(quat_mul(i, j), k), -one)  # i j k = -1


def test_product_identity_inverse_associative_norm():
    a, b, c = _random_unit(50, 1), _random_unit(50, 2), _random_unit(50, 3)
    one = torch.tensor([1.0, 0.0, 0.0, 0.0], dtype=torch.float64).expand(50, 4)
    torch.testing.assert_close(quat_mul(a, one), a)
    torch.testing.assert_close(quat_mul(one, a), a)
    torch.testing.assert_close(quat_mul(a, _conj(a)), one)
    torch.testing.assert_close(quat_mul(quat_mul(a, b), c), quat_mul(a, quat_mul(b, c)))
    torch.testing.assert_close(quat_mul(a, b).norm(dim=-1), torch.ones(50, dtype=torch.float64))


def test_matrix_of_product_is_product_of_matrices():
    a, b = _random_unit(50, 4), _random_unit(50, 5)
    torch.testing.assert_close(quat_to_matrix(quat_mul(a, b)), quat_to_matrix(a) @ quat_to_matrix(b))


def test_rotation_matrix_orthonormal_and_proper():
    r = quat_to_matrix(_random_unit(100, 6))
    eye = torch.eye(3, dtype=torch.float64).expand(100, 3, 3)
    torch.testing.assert_close(r @ r.transpose(-1, -2), eye)
    torch.testing.assert_close(torch.linalg.det(r), torch.ones(100, dtype=torch.float64))


def test_matrix_rotates_like_the_quaternion_sandwich():
    q = _random_unit(20, 7)
    v = torch.randn(20, 3, generator=torch.Generator().manual_seed(8), dtype=torch.float64)
    vq = torch.cat((torch.zeros(20, 1, dtype=torch.float64), v), -1)
    rotated = quat_mul(quat_mul(q, vq), _conj(q))[:, 1:]
    torch.testing.assert_close((quat_to_matrix(q) @ v[..., None])[..., 0], rotated)


def test_yaw_quaternion_turns_body_x_by_yaw():
    r = quat_to_matrix(quat_from_yaw(torch.tensor(math.pi / 2)))
    torch.testing.assert_close(r @ torch.tensor([1.0, 0.0, 0.0]), torch.tensor([0.0, 1.0, 0.0]))
    torch.testing.assert_close(r @ torch.tensor([0.0, 0.0, 1.0]), torch.tensor([0.0, 0.0, 1.0]))


def test_yaw_round_trip():
    yaw = torch.linspace(-3.1, 3.1, 63)
    torch.testing.assert_close(yaw_of(quat_from_yaw(yaw)), yaw, atol=1e-6, rtol=0)
    # -q is the same rotation
    torch.testing.assert_close(yaw_of(-quat_from_yaw(yaw)), yaw, atol=1e-6, rtol=0)


def test_yaw_of_ignores_pitch_and_roll_of_the_heading():
    yaw = torch.tensor(0.7)
    pitch = torch.tensor([math.cos(0.2), 0.0, math.sin(0.2), 0.0])  # 0.4 rad about body y
    q = quat_mul(quat_from_yaw(yaw), pitch)
    torch.testing.assert_close(yaw_of(q), yaw)


def test_wrap_angle_values():
    a = torch.tensor([0.0, 1.0, -1.0, 3.0, 4.0, -4.0, 7.0, -7.0, 2 * math.pi, 10 * math.pi + 0.5])
    expect = torch.tensor([0.0, 1.0, -1.0, 3.0, 4.0 - 2 * math.pi, -4.0 + 2 * math.pi, 7.0 - 2 * math.pi,
                           -7.0 + 2 * math.pi, 0.0, 0.5])
    torch.testing.assert_close(wrap_angle(a), expect, atol=1e-5, rtol=0)  # float32 ulp at 31 rad is 4e-6
    big = torch.linspace(-50.0, 50.0, 1001)
    w = wrap_angle(big)
    assert (w >= -math.pi).all() and (w <= math.pi).all()
    torch.testing.assert_close(torch.cos(w), torch.cos(big), atol=1e-4, rtol=0)


def test_wrap_angle_half_open_interval_as_documented():
    assert float(wrap_angle(torch.tensor(math.pi, dtype=torch.float64))) == pytest.approx(-math.pi)
