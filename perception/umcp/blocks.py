"""Building blocks of the UMCP network (YOLOv12-n style), written from the published descriptions.

Conv-BN-SiLU, the C3k2 cross-stage block, the A2C2f residual aggregation block with area
attention (R-ELAN), and OFEM, the orientation feature enhancement module of the UMCP paper.
Tensors are ``(B, C, H, W)``.
"""

from __future__ import annotations

import torch
from torch import nn


class Conv(nn.Module):
    """Convolution, batch norm, SiLU (``act=False`` leaves the activation out)."""

    def __init__(self, c1: int, c2: int, k: int = 1, s: int = 1, g: int = 1, act: bool = True) -> None:
        super().__init__()
        self.conv = nn.Conv2d(c1, c2, k, s, k // 2, groups=g, bias=False)
        self.bn = nn.BatchNorm2d(c2, eps=1e-3, momentum=0.03)
        self.act = nn.SiLU() if act else nn.Identity()

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.act(self.bn(self.conv(x)))


class Bottleneck(nn.Module):
    """Two k x k convs with an optional residual."""

    def __init__(self, c1: int, c2: int, shortcut: bool = True, k: int = 3, e: float = 0.5) -> None:
        super().__init__()
        c_ = int(c2 * e)
        self.cv1 = Conv(c1, c_, k)
        self.cv2 = Conv(c_, c2, k)
        self.add = shortcut and c1 == c2

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        y = self.cv2(self.cv1(x))
        return x + y if self.add else y


class C3k(nn.Module):
    """CSP block with ``n`` k x k bottlenecks on one of two 1x1 branches."""

    def __init__(self, c1: int, c2: int, n: int = 2, shortcut: bool = True, k: int = 3, e: float = 0.5) -> None:
        super().__init__()
        c_ = int(c2 * e)
        self.cv1 = Conv(c1, c_)
        self.cv2 = Conv(c1, c_)
        self.m = nn.Sequential(*(Bottleneck(c_, c_, shortcut, k, e=1.0) for _ in range(n)))
        self.cv3 = Conv(2 * c_, c2)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.cv3(torch.cat((self.m(self.cv1(x)), self.cv2(x)), 1))


class C3k2(nn.Module):
    """Cross-stage partial block: split, run ``n`` inner blocks in a chain, concatenate every stage."""

    def __init__(self, c1: int, c2: int, n: int = 1, c3k: bool = False, e: float = 0.5, shortcut: bool = True) -> None:
        super().__init__()
        self.c = int(c2 * e)
        self.cv1 = Conv(c1, 2 * self.c)
        self.cv2 = Conv((2 + n) * self.c, c2)
        self.m = nn.ModuleList(
            C3k(self.c, self.c, 2, shortcut) if c3k else Bottleneck(self.c, self.c, shortcut, e=1.0) for _ in range(n)
        )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        y = list(self.cv1(x).chunk(2, 1))
        for m in self.m:
            y.append(m(y[-1]))
        return self.cv2(torch.cat(y, 1))


class AreaAttention(nn.Module):
    """Multi-head self-attention inside ``area`` equal stripes of the flattened feature map.

    Splitting the ``H*W`` tokens into ``area`` contiguous stripes cuts the cost by ``area`` while
    keeping a large receptive field (YOLOv12's area attention). A depthwise conv on the values adds
    position information. ``H*W`` must be divisible by ``area``.
    """

    def __init__(self, dim: int, num_heads: int, area: int = 1) -> None:
        super().__init__()
        self.area = area
        self.num_heads = num_heads
        self.head_dim = dim // num_heads
        self.qkv = Conv(dim, 3 * dim, 1, act=False)
        self.proj = Conv(dim, dim, 1, act=False)
        self.pe = Conv(dim, dim, 7, 1, g=dim, act=False)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        b, c, h, w = x.shape
        n = h * w
        if n % self.area:
            raise ValueError(f"area attention: {h}x{w} tokens do not split into {self.area} areas")
        qkv = self.qkv(x).flatten(2).transpose(1, 2)  # (B, N, 3C)
        a = self.area
        qkv = qkv.reshape(b * a, n // a, 3, self.num_heads, self.head_dim).permute(2, 0, 3, 1, 4)
        q, k, v = qkv[0], qkv[1], qkv[2]  # (B*a, heads, N/a, d)
        attn = (q @ k.transpose(-2, -1)) * (self.head_dim**-0.5)
        out = attn.softmax(dim=-1) @ v  # (B*a, heads, N/a, d)
        out = out.permute(0, 2, 1, 3).reshape(b, n, c).transpose(1, 2).reshape(b, c, h, w)
        v_map = v.permute(0, 2, 1, 3).reshape(b, n, c).transpose(1, 2).reshape(b, c, h, w)
        return self.proj(out + self.pe(v_map))


class AttentionBlock(nn.Module):
    """Area attention then an MLP, each with a residual."""

    def __init__(self, dim: int, num_heads: int, mlp_ratio: float = 1.2, area: int = 1) -> None:
        super().__init__()
        hidden = int(dim * mlp_ratio)
        self.attn = AreaAttention(dim, num_heads, area)
        self.mlp = nn.Sequential(Conv(dim, hidden, 1), Conv(hidden, dim, 1, act=False))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = x + self.attn(x)
        return x + self.mlp(x)


class A2C2f(nn.Module):
    """Residual efficient layer aggregation (R-ELAN) with area-attention blocks.

    ``attention=False`` uses C3k blocks instead (the neck's variant). With attention, the block's
    output is added to its input through a small learnable scale, which keeps deep attention
    stacks stable at the start of training.
    """

    def __init__(self, c1: int, c2: int, n: int = 1, attention: bool = True, area: int = 1, e: float = 0.5, mlp_ratio: float = 1.2) -> None:
        super().__init__()
        c_ = int(c2 * e)
        if attention and c_ % 32:
            raise ValueError(f"A2C2f: hidden width {c_} must be a multiple of 32 (one head per 32 channels)")
        self.cv1 = Conv(c1, c_)
        self.cv2 = Conv((1 + n) * c_, c2)
        if attention:
            self.m = nn.ModuleList(
                nn.Sequential(*(AttentionBlock(c_, c_ // 32, mlp_ratio, area) for _ in range(2))) for _ in range(n)
            )
        else:
            self.m = nn.ModuleList(C3k(c_, c_, 2, shortcut=True) for _ in range(n))
        self.gamma = nn.Parameter(0.01 * torch.ones(c2)) if attention and c1 == c2 else None

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        y = [self.cv1(x)]
        for m in self.m:
            y.append(m(y[-1]))
        out = self.cv2(torch.cat(y, 1))
        if self.gamma is not None:
            return x + self.gamma.view(1, -1, 1, 1) * out
        return out


class ChannelAttention(nn.Module):
    """Squeeze-and-excitation: global average pool, two 1x1 convs (ReLU between), sigmoid gate."""

    def __init__(self, c: int, reduction: int = 4) -> None:
        super().__init__()
        hidden = max(8, c // reduction)
        self.fc = nn.Sequential(nn.Conv2d(c, hidden, 1), nn.ReLU(), nn.Conv2d(hidden, c, 1), nn.Sigmoid())

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return x * self.fc(x.mean(dim=(2, 3), keepdim=True))


class SpatialAttention(nn.Module):
    """Channel-wise mean and max maps, a 7x7 conv and a sigmoid gate over positions."""

    def __init__(self, k: int = 7) -> None:
        super().__init__()
        self.conv = nn.Conv2d(2, 1, k, padding=k // 2)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        desc = torch.cat((x.mean(dim=1, keepdim=True), x.amax(dim=1, keepdim=True)), 1)
        return x * torch.sigmoid(self.conv(desc))


class OFEM(nn.Module):
    """Orientation feature enhancement: ``Conv(X + SA(CA(X)))`` (UMCP paper, section III-C)."""

    def __init__(self, c1: int, c2: int) -> None:
        super().__init__()
        self.ca = ChannelAttention(c1)
        self.sa = SpatialAttention()
        self.proj = Conv(c1, c2, 1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.proj(x + self.sa(self.ca(x)))


class Projection(nn.Module):
    """The ablation's stand-in for OFEM: the same projection conv without the attention."""

    def __init__(self, c1: int, c2: int) -> None:
        super().__init__()
        self.proj = Conv(c1, c2, 1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.proj(x)
