"""Views into the two flat arrays for the generated code: the kinds' tables, the signals and the
hub blocks (compiled).

A view made by slicing carries the array's reference count, updated atomically when it is made
and dropped: for the ten kinds of the start-up, forty views per evaluation cost about 1 µs, as
much as a fifth of the right-hand side. These views are made from the element's address
instead (``numba.carray``), without a reference: valid while the flat arrays live, which they do
for the whole call that makes them.
"""

from numba import carray, njit, types
from numba.extending import intrinsic


@intrinsic
def element_pointer(typingctx, array, index):
    """Address of ``array[index]`` (a 1-D contiguous array) as a typed pointer."""
    if not isinstance(array, types.Array) or not isinstance(index, types.Integer):
        return None
    signature = types.CPointer(array.dtype)(array, index)

    def codegen(context, builder, signature, args):
        view = context.make_array(signature.args[0])(context, builder, args[0])
        offset = context.cast(builder, args[1], signature.args[1], types.intp)
        return builder.gep(view.data, [offset])

    return signature, codegen


@njit(cache=True)
def flat(array, start, size):
    """``array[start:start + size]`` without a reference (see the module's docstring)."""
    return carray(element_pointer(array, start), (size,))


@njit(cache=True)
def tables(F, I, k):
    """Kind ``k``'s parameter table p, links l, state offsets x and data blob d (see the
    assembler's descriptor layout)."""
    h = I[1] + 9 * k
    n = I[h + 1]
    p = carray(element_pointer(F, I[h]), (n, I[h + 2]))
    l = carray(element_pointer(I, I[h + 3]), (n, I[h + 4]))
    x = flat(I, I[h + 5], n)
    d = flat(F, I[h + 6], I[h + 7])
    return p, l, x, d
