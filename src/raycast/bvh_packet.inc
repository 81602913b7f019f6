// The 8-ray packet traversal of Bvh::intersect8, included twice by bvh.cpp: once for the x86-64
// baseline (the 8-lane vectors as pairs of SSE registers) and once under #pragma GCC
// target("avx2") (one AVX register each, the mask in one vmovmskps). Both run the same IEEE
// single-precision operations per lane, in the same order, so their results are the same bits.
// Not a header of its own: it expects bvh.cpp's F8, I8, PacketIn, PacketOut, PacketEntry and
// constants, and PRISM_PACKET_BITS(m) (the lanes of a comparison result as a bit mask).

inline unsigned bits(I8 m) { return PRISM_PACKET_BITS(m); }
inline F8 vmin(F8 a, F8 b) { return a < b ? a : b; }
inline F8 vmax(F8 a, F8 b) { return a > b ? a : b; }
inline F8 load(const float* p) {
    F8 v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}
inline void store(float* p, F8 v) { __builtin_memcpy(p, &v, sizeof v); }
inline float hmin(F8 v) {
    v = vmin(v, __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3));
    v = vmin(v, __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5));
    v = vmin(v, __builtin_shufflevector(v, v, 1, 0, 3, 2, 5, 4, 7, 6));
    return v[0];
}

/// The closest hits of the packet `in` in the tree (nodes, packets; primIds: slot -> input
/// triangle): per lane t, u, v and the slot (4 packet + lane) of the triangle, or slot -1. An
/// equal t goes to the later input triangle, as in Bvh::intersect.
inline void traverse8(const Bvh::Node* nodes, const Bvh::Packet* packets, const std::uint32_t* primIds,
                      const PacketIn& in, PacketOut& out) {
    const unsigned lanes = (1u << in.count) - 1;
    const int nr0 = in.nearRow[0], nr1 = in.nearRow[1], nr2 = in.nearRow[2];
    const int fr0 = in.farRow[0], fr1 = in.farRow[1], fr2 = in.farRow[2];
    const int kx = in.kx, ky = in.ky, kz = in.kz;
    // BoxRay per lane: origin and 1 / direction, a zero component replaced by +-1e-18.
    const I8 absMask = kAbs + I8{};
    F8 dir[3], inv[3];
    for (int a = 0; a < 3; ++a) {
        dir[a] = load(in.d[a]);
        const I8 db = reinterpret_cast<I8>(dir[a]);
        const F8 tiny = reinterpret_cast<F8>((db & ~absMask) | reinterpret_cast<I8>(1e-18f + F8{}));
        inv[a] = 1.0f / (reinterpret_cast<F8>(db & absMask) < 1e-18f ? tiny : dir[a]);
    }
    const F8 ox = load(in.o[0]), oy = load(in.o[1]), oz = load(in.o[2]), ix = inv[0], iy = inv[1], iz = inv[2];
    // WatertightRay per lane: the origin in the sheared axes, the shear.
    const F8 okx = load(in.o[kx]), oky = load(in.o[ky]), okz = load(in.o[kz]);
    const F8 sx = dir[kx] / dir[kz], sy = dir[ky] / dir[kz], sz = 1.0f / dir[kz];
    const F8 tMin = load(in.tMin);
    F8 tMax = load(in.tMax);
    const F8 widen = kWiden + F8{}, inf = kInf + F8{}, zero = F8{};
    F8 hitU = zero, hitV = zero, tCull = tMax;
    I8 hitSlot = I8{-1, -1, -1, -1, -1, -1, -1, -1};
    I8 hitPrim = hitSlot;  // the input triangle of hitSlot (< 2^27: fits)
    PacketEntry stack[kStackSize];
    int sp = 0;
    std::uint32_t current = 0;
    for (;;) {
        while (!(current & kLeafBit)) {
            const Bvh::Node& n = nodes[current];
            // Each child's box against the 8 rays: the same operations as WideBoxRay per lane.
            F8 near[4];
            float key[4];
            unsigned hitChildren = 0;
            for (int c = 0; c < 4; ++c) {
                if (n.child[c] == Bvh::kEmpty) continue;
                const F8 nx = (n.bounds[nr0][c] - ox) * ix;
                const F8 ny = (n.bounds[nr1][c] - oy) * iy;
                const F8 nz = (n.bounds[nr2][c] - oz) * iz;
                const F8 fx = (n.bounds[fr0][c] - ox) * ix;
                const F8 fy = (n.bounds[fr1][c] - oy) * iy;
                const F8 fz = (n.bounds[fr2][c] - oz) * iz;
                const F8 tn = vmax(vmax(nx, ny), vmax(nz, tMin));
                const F8 tf = vmin(vmin(fx, fy), fz) * widen;
                const I8 enter = tn <= vmin(tf, tCull);
                if (!(bits(enter) & lanes)) continue;
                near[c] = enter ? tn : inf;
                key[c] = hmin(near[c]);
                hitChildren |= 1u << c;
            }
            if (hitChildren == 0) goto pop;
            // Nearest (by the packet's smallest entry distance) next, the others pushed far to near.
            int order[4], m = 0;
            for (unsigned h = hitChildren; h; h &= h - 1) {
                const int c = __builtin_ctz(h);
                int j = m++;
                while (j > 0 && key[order[j - 1]] < key[c]) {
                    order[j] = order[j - 1];
                    --j;
                }
                order[j] = c;
            }
            for (int j = 0; j + 1 < m; ++j) stack[sp++] = {near[order[j]], n.child[order[j]]};
            current = n.child[order[m - 1]];
        }
        {
            // Leaf: each triangle against the 8 rays (the watertight kernel, per lane as in PacketRay).
            const std::uint32_t firstPacket = (current & ~kLeafBit) >> kCountBits, triCount = current & kCountMask;
            for (std::uint32_t j = 0; j < triCount; ++j) {
                const Bvh::Packet& p = packets[firstPacket + j / 4];
                const std::uint32_t lane = j % 4;
                const F8 az0 = p.corner[kz][lane] - okz;
                const F8 bz0 = p.corner[3 + kz][lane] - okz;
                const F8 cz0 = p.corner[6 + kz][lane] - okz;
                const F8 ax = (p.corner[kx][lane] - okx) - sx * az0;
                const F8 ay = (p.corner[ky][lane] - oky) - sy * az0;
                const F8 bx = (p.corner[3 + kx][lane] - okx) - sx * bz0;
                const F8 by = (p.corner[3 + ky][lane] - oky) - sy * bz0;
                const F8 cx = (p.corner[6 + kx][lane] - okx) - sx * cz0;
                const F8 cy = (p.corner[6 + ky][lane] - oky) - sy * cz0;
                F8 u = cx * by - cy * bx;
                F8 v = ax * cy - ay * cx;
                F8 w = bx * ay - by * ax;
                const unsigned zeros = bits((u == zero) | (v == zero) | (w == zero)) & lanes;
                if (zeros) [[unlikely]] {
                    for (int i = 0; i < 8; ++i)
                        if (zeros & (1u << i)) {
                            u[i] = float(double(cx[i]) * double(by[i]) - double(cy[i]) * double(bx[i]));
                            v[i] = float(double(ax[i]) * double(cy[i]) - double(ay[i]) * double(cx[i]));
                            w[i] = float(double(bx[i]) * double(ay[i]) - double(by[i]) * double(ax[i]));
                        }
                }
                const I8 allPos = (u >= zero) & (v >= zero) & (w >= zero);
                const I8 allNeg = (u <= zero) & (v <= zero) & (w <= zero);
                const F8 det = (u + v) + w;
                const F8 tScaled = (u * (sz * az0) + v * (sz * bz0)) + w * (sz * cz0);
                const F8 inv = 1.0f / det;
                const F8 t = tScaled * inv;
                const int slot = int(4 * (firstPacket + j / 4) + lane);
                const I8 slotV = slot + I8{};
                const I8 primV = std::int32_t(primIds[slot]) + I8{};
                const I8 ok = (allPos | allNeg) & (det != zero) & (t >= tMin) & (t <= tMax) &
                              ((t < tMax) | (primV > hitPrim));
                if (!(bits(ok) & lanes)) continue;
                tMax = ok ? t : tMax;
                hitU = ok ? v * inv : hitU;
                hitV = ok ? w * inv : hitV;
                hitSlot = ok ? slotV : hitSlot;
                hitPrim = ok ? primV : hitPrim;
                const F8 absT = reinterpret_cast<F8>(reinterpret_cast<I8>(t) & absMask);
                tCull = ok ? t + absT * 0x1p-16f : tCull;  // cullLimit(t), per lane
            }
        }
    pop:
        for (;;) {
            if (sp == 0) {
                store(out.t, tMax);
                store(out.u, hitU);
                store(out.v, hitV);
                __builtin_memcpy(out.slot, &hitSlot, sizeof hitSlot);
                return;
            }
            const PacketEntry& e = stack[--sp];
            if (bits(e.tNear <= tCull) & lanes) {
                current = e.ref;
                break;
            }
        }
    }
}
